# The planning library: never MuJoCo, GL, FFmpeg, sim/ or render/ (DESIGN.md).
add_subdirectory(map)
add_subdirectory(search)
add_subdirectory(trajectory)
add_subdirectory(optimize)
add_subdirectory(manager)
