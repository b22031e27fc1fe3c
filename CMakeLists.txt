cmake_minimum_required(VERSION 3.22)
project(panopose VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PANOPOSE_BUILD_GUI "Build the ImGui/GLFW/OpenGL user interface" ON)
option(PANOPOSE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PANOPOSE_BUILD_BENCH "Build benchmarks" ON)
option(PANOPOSE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(PANOPOSE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d dnn)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Where panopose keeps generated data (demo scene, converted models): outside the source tree.
set(PANOPOSE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(engine)
if(PANOPOSE_BUILD_GUI)
  add_subdirectory(third_party)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(PANOPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
