# SPDX-License-Identifier: MIT
# The comparison report (scripts/report/soilbin_report.py, system python + Debian matplotlib)
# on a synthetic run directory written by the test: figures, Table 4 numbers, bad input.
add_test(NAME report.soilbin_report
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_soilbin_report.py)
set_tests_properties(report.soilbin_report PROPERTIES TIMEOUT 300
  ENVIRONMENT "SOILBIN_REPORT=${PROJECT_SOURCE_DIR}/scripts/report/soilbin_report.py;MPLBACKEND=Agg;MPLCONFIGDIR=${CMAKE_BINARY_DIR}/test_artefacts/mplconfig")
