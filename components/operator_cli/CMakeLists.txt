# `vigor op`: operator commands and cell status.
vigor_add_executable(vigor-op SOURCES main.cpp DEPS vigor_runtime CLI11::CLI11)
