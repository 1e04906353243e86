# plans_records: the stored track, fixes and events as the API's pages (plansd's /track, /fixes,
# /events and plansctl's offline --db reading).
add_library(plans_records STATIC stored_records.cpp)
target_include_directories(plans_records PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plans_records PUBLIC plans_api plans_storage)
plans_warnings(plans_records)
