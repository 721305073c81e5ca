# Tests of tandem_server over real sockets on 127.0.0.1 (httplib's client is the peer).
tandem_add_test(server_test LABELS unit
  SOURCES http_server_test.cc event_hub_test.cc mjpeg_stream_test.cc internal_router_test.cc
  LIBS tandem::server PkgConfig::HTTPLIB)

# A stand-in workstation serving the page's API with generated images: for developing the
# page, and the browser tests' target until the real `tandem` executable exists.
add_executable(fake_workstation fake_workstation.cc)
target_link_libraries(fake_workstation PRIVATE tandem::server tandem::common)
tandem_target_warnings(fake_workstation)
