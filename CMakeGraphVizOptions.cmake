# `cmake --graphviz`: the one graph of the project's targets and what they
# link (docs/targets.dot, checked by tests/integration/dependency_test.cpp).
set(GRAPHVIZ_GRAPH_NAME "magdot")
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
set(GRAPHVIZ_CUSTOM_TARGETS FALSE)
# The project's targets and what they link directly; not the dependencies'
# own dependencies.
set(GRAPHVIZ_IGNORE_TARGETS "^/" "^-l" "^OpenSSL::" "^Threads::" "^dl$" "^rt$" "^foonathan_memory$"
    "^tinyxml2::" "^gflags$" "^glog::")
