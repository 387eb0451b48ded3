semnav_module(scenes LAYER scenes
  SOURCES scene_options.cpp generator.cpp png_encode.cpp png_decode.cpp
          internal/mesh_builder.cpp internal/texture_gen.cpp internal/ground_textures.cpp internal/png.cpp
          internal/gltf_writer.cpp internal/town_builder.cpp internal/town_road_surface.cpp internal/town_furniture.cpp
          internal/town_actors.cpp internal/actor_motion.cpp internal/top_down.cpp
  DEPS nav/core
  EXTERNAL TinyGLTF::TinyGLTF semnav_dep_libdeflate)
