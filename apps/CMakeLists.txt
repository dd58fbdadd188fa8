# The `avatar` command line: thin verbs over the library.
add_executable(avatar_cli main.cpp cli_args.cpp print_avatar.cpp verb_build.cpp verb_demo.cpp verb_info.cpp verb_sand.cpp verb_step_bench.cpp verb_deposit.cpp verb_triaxial.cpp verb_analyze.cpp verb_diagnose.cpp verb_imaging.cpp)
set_target_properties(avatar_cli PROPERTIES OUTPUT_NAME avatar)
target_link_libraries(avatar_cli PRIVATE avatar_imaging avatar_diagnose avatar_analysis avatar_plot avatar_dem avatar_shape avatar_vdb avatar_warnings)
install(TARGETS avatar_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
