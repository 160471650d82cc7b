eva_add_test(map_test)
eva_add_test(use_cases_test)
