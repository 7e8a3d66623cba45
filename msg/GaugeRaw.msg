# Raw strain-gauge sample as received from the DAQ (recorded next to the calibrated force).
Header header                # stamp: device time mapped to ROS time
int64 device_time_us
uint32 sequence
int8 channel
int32 raw_counts
