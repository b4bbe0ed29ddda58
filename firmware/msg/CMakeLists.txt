# firmware/msg: one header per topic (plain structs with a field table, see core/msg_format.h) and
# topics.h, the board's set of topics. Header-only; part of nnfc_fw_core (firmware/core/CMakeLists.txt).
