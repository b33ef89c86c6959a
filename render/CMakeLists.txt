add_library(quadsim_render gl_context.cpp scene_renderer.cpp depth_renderer.cpp video_encoder.cpp)
target_include_directories(quadsim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_render PUBLIC quadsim_mujoco Eigen3::Eigen PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG)
