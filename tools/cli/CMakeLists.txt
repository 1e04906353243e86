# plans_cli: what PLANS's command-line programs (plansctl, plans-sim) share: strict option parsing
# and the command table (dispatch, --help, usage errors, exit status).
add_library(plans_cli STATIC args.cpp program.cpp)
target_include_directories(plans_cli PUBLIC ${PROJECT_SOURCE_DIR})
plans_warnings(plans_cli)
