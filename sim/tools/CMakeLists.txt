# ctxsar_generate_world: writes a generated world (sim/world_generator.cpp) into a folder and can
# render a picture of it (cairo, linked here only). maps/german_open_2008/ is its output.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_executable(ctxsar_generate_world generate_world.cpp)
target_link_libraries(ctxsar_generate_world PRIVATE ctxsar::sim CLI11::CLI11 PkgConfig::CAIRO)
ctxsar_target_defaults(ctxsar_generate_world)
