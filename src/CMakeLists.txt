# One library per module; a module links only what is below it, so the direction is enforced:
#   base  ←  scene, image  ←  reference           (no Vulkan)
#   base  ←  shader (SPIR-V, no Vulkan)  ←  vk  ←  render (+ scene, image)  ←  present  ←  app
#   render  ←  validate (the checks of `halfway validate`)  ←  app
#   render  ←  compose (the split view's images: on the CPU, and into a window's frame)  ←  app
#   vk  ←  overlay (Dear ImGui's draw data over a frame's target)  ←  app
# (present: swapchain, frames in flight, submit/present; GLFW stays in app).
add_subdirectory(base)
add_subdirectory(shading)
add_subdirectory(scene)
add_subdirectory(image)
add_subdirectory(reference)
add_subdirectory(shader)
add_subdirectory(vk)
add_subdirectory(render)
add_subdirectory(validate)
add_subdirectory(compose)
add_subdirectory(present)
add_subdirectory(overlay)
add_subdirectory(app)
