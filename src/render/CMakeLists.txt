# render: the passes, pipelines and frame over vk/; turns a scene into images.
add_library(halfway_render STATIC gpu_scene.cpp textures.cpp scene_resources.cpp frame_inputs.cpp
  forward_pass.cpp forward_shading.cpp frame_targets.cpp frame_recording.cpp renderer.cpp
  live_renderer.cpp decode_table.cpp gamma_pass.cpp compute_pass.cpp bench_copy.cpp
  pipeline_interface.cpp pipeline_probe.cpp shader_names.cpp file_shading.cpp pixel_readback.cpp)
target_link_libraries(halfway_render PUBLIC halfway_vk halfway_scene halfway_image halfway_shading)
add_dependencies(halfway_render halfway_shaders)
