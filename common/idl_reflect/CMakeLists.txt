# Run-time reflection of IDL types: parse a self-contained IDL text, decode CDR payloads of any of
# its types into JSON, read single fields by path. No DDS inside (tools, recorder, plots).
vigor_add_library(vigor_idl_reflect
  SOURCES src/idl_lexer.cpp src/idl_parser.cpp src/schema.cpp src/cdr_walker.cpp src/decode.cpp
          src/field_path.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json)
