# Prism's libraries, one per folder, linked strictly downwards (a module never reaches back up the chain):
#   core  <- image, shader  <- vk  <- (ibl, scene, interact, gpu, passes) <- app <- window <- main (prism-render)
# Each folder's CMakeLists.txt defines its library.
add_subdirectory(core)
add_subdirectory(image)
add_subdirectory(shader)
add_subdirectory(vk)

add_subdirectory(ibl)
add_subdirectory(scene)
add_subdirectory(interact)
add_subdirectory(gpu)
add_subdirectory(passes)
add_subdirectory(app)
add_subdirectory(window)
add_subdirectory(main)
