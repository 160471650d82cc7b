eva_add_test(astar_test)
eva_add_test(guide_path_test)
eva_add_test(route_test)
eva_add_test(route_guide_test)
