# Writes a C++ source defining `const char NAME[]` as the text of IN, at build time:
#   cmake -DIN=page.html -DOUT=page.cpp -DNAME=kPage -DNAMESPACE=halfdr::cli -P embed_text.cmake
# The text goes in as a raw string literal; IN must not hold its delimiter.
file(READ "${IN}" text)
set(delimiter "halfdr_embedded")
string(FIND "${text}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} holds the raw string delimiter )${delimiter}\"")
endif()
file(WRITE "${OUT}.tmp" "// Generated from ${IN} by cmake/embed_text.cmake; do not edit.\n"
     "namespace ${NAMESPACE} {\nextern const char ${NAME}[];\nconst char ${NAME}[] = R\"${delimiter}(${text})${delimiter}\";\n}\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
