# The lab's keystore (security/keystore.h): authorities, identities and permissions drawn from the
# components' ports, revocation; OpenSSL's libcrypto. The bus side (which files a participant
# loads) is devre/runtime/security.h.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(devre_security STATIC src/keystore.cc src/grants.cc)
target_include_directories(devre_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_security PUBLIC devre_runtime PRIVATE OpenSSL::Crypto devre_warnings)
