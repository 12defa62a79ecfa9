add_library(mesoscan_evaluation metrics.cc experiments.cc)
target_link_libraries(mesoscan_evaluation
  PUBLIC mesoscan_recovery mesoscan_simulation mesoscan_decoding mesoscan_geometry mesoscan_io mesoscan_util)

mesoscan_add_test(evaluation_test
  SOURCES metrics_test.cc experiments_test.cc
  LINKS mesoscan_evaluation)
add_executable(dbg_tmp /tmp/dbg.cc)
add_executable(dbg2_tmp /tmp/dbg2.cc)
add_executable(dbg3_tmp /tmp/dbg3.cc)
target_link_libraries(dbg3_tmp PRIVATE mesoscan_evaluation)
target_link_libraries(dbg2_tmp PRIVATE mesoscan_evaluation)
target_link_libraries(dbg_tmp PRIVATE mesoscan_evaluation)
