add_subdirectory(plansctl)
