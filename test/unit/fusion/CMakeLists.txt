# SPDX-License-Identifier: MIT
soilbin_add_unit_test(fusion_config_test
  SOURCES fusion_config_test.cpp
  LIBS soilbin_fusion)
# Real recordings in test/data/imu/, stored gzip-compressed and read with zlib.
find_package(ZLIB REQUIRED)
soilbin_add_unit_test(fusion_real_data_test
  SOURCES fusion_real_data_test.cpp fusion_test_data.cpp
  LIBS soilbin_fusion ZLIB::ZLIB)
soilbin_add_unit_test(fusion_core_test
  SOURCES fusion_core_test.cpp synthetic_pass.cpp
  LIBS soilbin_fusion)
soilbin_add_unit_test(fusion_synthetic_test
  SOURCES fusion_synthetic_test.cpp synthetic_pass.cpp
  LIBS soilbin_fusion soilbin_sensors)
