// The message of the CodecError a callable throws; a test failure when it throws something
// else or nothing. Shared by the CDR and codec tests.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <tether/message_registry.hpp>

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const tether::CodecError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a CodecError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error";
  return "";
}
