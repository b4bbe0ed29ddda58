# cmake -DINPUT=file -DOUTPUT=out.cpp -DNAME=symbol -P embed_file.cmake
# Writes `alignas(16) extern const unsigned char NAME[]` and `extern const unsigned int NAME_len` with
# the file's bytes (the content `xxd -i` gives), so test data is embedded at build time, never copied
# into the repository.
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" nhex)
math(EXPR len "${nhex} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "((0x..,){16})" "\\1\n  " bytes "${bytes}")
file(WRITE "${OUTPUT}.tmp"
  "// Generated from ${INPUT} by embed_file.cmake; do not edit.\n"
  "extern \"C\" {\n"
  "alignas(16) extern const unsigned char ${NAME}[] = {\n  ${bytes}\n};\n"
  "extern const unsigned int ${NAME}_len = ${len};\n"
  "}\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
