# Raw MARG/IMU sample as received from the sensor (recorded next to sensor_msgs/Imu).
Header header                # stamp: device time mapped to ROS time
int64 device_time_us
uint32 sequence
int32[3] accel_counts
int32[3] gyro_counts
int32[3] mag_counts
uint8 flags
