add_library(quadsim_render gl_context.cpp scene_renderer.cpp depth_renderer.cpp video_encoder.cpp)
target_include_directories(quadsim_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
target_link_libraries(quadsim_render PUBLIC quadsim_mujoco Eigen3::Eigen PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG)
set_target_properties(quadsim_render PROPERTIES EXPORT_NAME render)
