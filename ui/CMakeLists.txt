# panopose_ui: the ImGui/GLFW/OpenGL desktop UI. Depends on the engine; the engine
# never depends on it.
file(GLOB PANOPOSE_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)

# shaders/*.glsl → generated/ui/shaders_embedded.h, regenerated when a shader changes.
file(GLOB PANOPOSE_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(PANOPOSE_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/ui/shaders_embedded.h)
add_custom_command(
  OUTPUT ${PANOPOSE_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders
          -DOUTPUT=${PANOPOSE_SHADER_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${PANOPOSE_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(panopose_ui STATIC ${PANOPOSE_UI_SOURCES} ${PANOPOSE_SHADER_HEADER})
target_include_directories(panopose_ui PUBLIC ${PROJECT_SOURCE_DIR}
                                              ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(panopose_ui PUBLIC panopose_engine panopose_imgui Threads::Threads)
