add_subdirectory(cli)
add_subdirectory(records)
add_subdirectory(plansctl)
