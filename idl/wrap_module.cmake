# Build-time helper: copies sightline.idl with its `module sightline` wrapped into
# `module sightline { module wire { ... } }` for fastddsgen only.
#
# Why: the generated C++ of `module sightline` would declare sightline::Command, sightline::Gains,
# sightline::Task, ... which collide with core's types of the same names (an ODR violation: the
# generated out-of-line constructors would replace core's). The generated C++ therefore lives in
# sightline::wire, and dds/ sets each type's wire name back to the contract's "sightline::X"
# (TopicDataType::setName) before registering it, so other vendors see exactly idl/sightline.idl.
#
# Usage: cmake -DIN=idl/sightline.idl -DOUT=build/.../sightline.idl -P wrap_module.cmake
file(READ "${IN}" text)
string(REGEX REPLACE "module[ \t\r\n]+sightline[ \t\r\n]*{" "module sightline { module wire {" wrapped "${text}")
if(wrapped STREQUAL text)
  message(FATAL_ERROR "wrap_module.cmake: no 'module sightline {' in ${IN}")
endif()
file(WRITE "${OUT}.tmp" "${wrapped}\n}; // module wire (added by idl/wrap_module.cmake)\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
