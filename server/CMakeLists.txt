# halfdr::server: the operator's view in a browser, an HTTP and WebSocket server (Boost.Beast,
# headers only) that serves halfdr serve's page and streams its frames. It knows nothing of
# what it streams: the pipeline, the test-bench and the simulator are not its dependencies.
halfdr_library(server
  SOURCES src/stream_server.cpp
  PUBLIC halfdr_common Boost::headers Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(halfdr_server PRIVATE ${HALFDR_BEAST_WARNINGS})
