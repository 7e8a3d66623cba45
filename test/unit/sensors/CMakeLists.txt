# SPDX-License-Identifier: MIT
soilbin_add_unit_test(sensors_tests
  SOURCES imu_model_test.cpp strain_gauge_model_test.cpp cart_model_test.cpp
  LIBS soilbin_sensors)
