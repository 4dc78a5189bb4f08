# DDS access without the C++ type: a pass-through type support, topic discovery (TopicGraph),
# raw readers and writers. Used by `vigor topic`, the recorder and the player.
vigor_add_library(vigor_dds_raw
  SOURCES src/raw_type.cpp src/topic_graph.cpp src/raw_subscriber.cpp src/raw_publisher.cpp
  PUBLIC_DEPS vigor_runtime fastrtps fastcdr
  DEPS spdlog::spdlog)
