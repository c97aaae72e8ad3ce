#validate : `halfway validate`'s checks below the command line — a module against the validator
#and the slot table, the covering arrays and the variant sweep on the device.
add_library(halfway_validate STATIC covering.cpp module_check.cpp variant_sweep.cpp)
    target_link_libraries(halfway_validate PUBLIC halfway_render)
