semnav_test(scenes SOURCES generator_test.cpp town_actors_test.cpp actor_motion_test.cpp scene_options_test.cpp
                    ground_textures_test.cpp DEPS scenes)
target_include_directories(test_scenes PRIVATE ${PROJECT_SOURCE_DIR}/scenes)
target_link_libraries(test_scenes PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO)
add_dependencies(test_scenes semnav)

# The PNG codec on its own (no semnav executable), so that it is in the sanitizer subset.
semnav_test(scenes/png SOURCES png_encode_test.cpp png_decode_test.cpp DEPS scenes)
target_link_libraries(test_scenes_png PRIVATE OpenImageIO::OpenImageIO)
