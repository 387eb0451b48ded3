semnav_test(scenes SOURCES generator_test.cpp town_actors_test.cpp actor_motion_test.cpp scene_options_test.cpp
                    png_encode_test.cpp png_decode_test.cpp ground_textures_test.cpp DEPS scenes)
target_include_directories(test_scenes PRIVATE ${PROJECT_SOURCE_DIR}/scenes)
target_link_libraries(test_scenes PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO)
add_dependencies(test_scenes semnav)
