add_subdirectory(ompl_peers)
add_subdirectory(cli)
