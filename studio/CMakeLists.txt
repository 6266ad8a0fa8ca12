# sbs_studio: `sbs studio`'s server over sbs_sim: the run on its own thread, snapshots at cycle
# boundaries, the HTTP interface (cpp-httplib) and the page (page/, embedded at build time).
add_library(sbs_studio STATIC session.cpp save_watcher.cpp snapshot.cpp server.cpp guarded_http.cpp page.cpp)
target_include_directories(sbs_studio PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_studio PUBLIC sbs_sim sbs_view sbs_lang httplib::httplib nlohmann_json::nlohmann_json
                                        Threads::Threads)
sbs_embed(sbs_studio studio_page_html ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html)
sbs_embed(sbs_studio studio_page_css ${CMAKE_CURRENT_SOURCE_DIR}/page/studio.css)
sbs_embed(sbs_studio studio_page_js ${CMAKE_CURRENT_SOURCE_DIR}/page/studio.js)
