# SPDX-License-Identifier: MIT
soilbin_add_unit_test(dem_contact_law_test SOURCES contact_law_test.cpp LIBS soilbin_dem)
soilbin_add_unit_test(dem_engine_test SOURCES engine_test.cpp LIBS soilbin_dem)
soilbin_add_unit_test(dem_mesh_test SOURCES mesh_test.cpp LIBS soilbin_dem)
soilbin_add_unit_test(dem_clump_test SOURCES clump_test.cpp LIBS soilbin_dem)
soilbin_add_unit_test(dem_workflow_test SOURCES workflow_test.cpp LIBS soilbin_dem)
soilbin_add_unit_test(dem_effects_test SOURCES effects_test.cpp LIBS soilbin_dem)
soilbin_add_unit_test(dem_config_test SOURCES config_test.cpp LIBS soilbin_dem)
soilbin_add_unit_test(dem_pair_kernel_test SOURCES pair_kernel_test.cpp LIBS soilbin_dem)
