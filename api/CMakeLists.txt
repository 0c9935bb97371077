# lass_api: scenario, vehicle and result vocabulary, JSON and validation. Depends on core.
file(GLOB LASS_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lass_api STATIC ${LASS_API_SOURCES})
target_link_libraries(lass_api PUBLIC lass_core nlohmann_json::nlohmann_json)
# The source tree's data/ and web/: where build/lass finds them (api/install_paths.h).
target_compile_definitions(lass_api PRIVATE LASS_SOURCE_DATA_DIR="${LASS_DATA_DIR}"
                                            LASS_SOURCE_WEB_DIR="${CMAKE_SOURCE_DIR}/web"
                                            LASS_CODE_VERSION="${LASS_CODE_VERSION}")
