# lass_server: `lass serve` — HTTP/JSON API and WebSocket telemetry (Boost.Beast/Asio 1.81,
# header-only; Boost.URL 1.81 parses request targets), worker pool, telemetry hub, spdlog logging.
# The OpenAPI document api/openapi.json is embedded at build time.
find_package(Boost 1.81 REQUIRED COMPONENTS url)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
file(READ ${CMAKE_SOURCE_DIR}/api/openapi.json LASS_OPENAPI_JSON)
configure_file(openapi_document.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)
file(GLOB LASS_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lass_server STATIC ${LASS_SERVER_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp)
target_include_directories(lass_server PUBLIC ${CMAKE_SOURCE_DIR})
# One raw string of the whole document (190 KB): beyond the 65,536 characters the standard asks
# every compiler to accept, which both GCC and Clang do; Clang's -Wpedantic says so.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp PROPERTIES
                            COMPILE_OPTIONS -Wno-overlength-strings)
target_link_libraries(lass_server PUBLIC lass_storage lass_api Boost::headers Boost::url
                                         spdlog::spdlog Threads::Threads)
target_compile_definitions(lass_server PUBLIC BOOST_ASIO_NO_DEPRECATED)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/api/openapi.json)
