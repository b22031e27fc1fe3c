find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per label; a test file joins a label by living in its folder.
#   engine/       unit         fast, pure engine
#   integration/  integration  several modules / the CLI end to end
#   realdata/     realdata     reads ../shared/data (skips when absent)
#   slow/         slow         long-running scenes
#   ui/           gui          needs a display (run under xvfb-run)
add_library(panopose_test_util STATIC test_util.cc)
target_link_libraries(panopose_test_util PUBLIC panopose_engine GTest::gtest)
target_compile_definitions(panopose_test_util PUBLIC
  PANOPOSE_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  PANOPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PANOPOSE_BINARY="$<TARGET_FILE:panopose>")

# Every test gets a timeout so one hang can never eat a CI run.
function(panopose_test_group name dir label timeout)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE panopose_test_util GTest::gtest_main GTest::gmock ${ARGN})
  add_dependencies(${name} panopose)
  gtest_discover_tests(${name}
    TEST_PREFIX "${dir}/"
    PROPERTIES LABELS ${label} TIMEOUT ${timeout}
    DISCOVERY_TIMEOUT 60)
endfunction()

panopose_test_group(engine_tests engine unit 300)
panopose_test_group(integration_tests integration integration 600)
panopose_test_group(realdata_tests realdata realdata 600)
panopose_test_group(slow_tests slow slow 900)
if(PANOPOSE_BUILD_GUI)
  panopose_test_group(ui_tests ui gui 300 panopose_ui)
endif()

add_test(NAME tools/engine_is_headless
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_engine_headers.sh ${PROJECT_SOURCE_DIR}/engine)
set_tests_properties(tools/engine_is_headless PROPERTIES LABELS unit TIMEOUT 60)
