# panopose_engine: the headless heart. It links only OpenCV, Eigen, Ceres and
# nlohmann-json and must never see an ImGui, GL or GLFW include path
# (tests/tools/check_engine_headers.sh enforces the source side of this rule).
file(GLOB_RECURSE PANOPOSE_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(panopose_engine STATIC ${PANOPOSE_ENGINE_SOURCES})
target_include_directories(panopose_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(panopose_engine
  PUBLIC ${OpenCV_LIBS} Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(panopose_engine SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(panopose_engine PUBLIC PANOPOSE_VERSION="${PROJECT_VERSION}")
