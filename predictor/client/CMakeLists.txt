# The client library a controller links: contacts by callback, tare and reset (needs only DDS).
contactfusion_library(contactfusion_client client
  src/contacts_client.cpp)
target_link_libraries(contactfusion_client PUBLIC contactfusion_dds)
find_package(Threads REQUIRED)
target_link_libraries(contactfusion_client PUBLIC Threads::Threads)
