// `dosator verify --engine liggghts` without LIGGGHTS: a missing program is a run failure (exit 1) that says
// to install the Debian package; a bad --cases pattern or work folder is bad input (InputError, exit 2).
#include "dosator/error.hpp"
#include "dosator/verification/liggghts_verify.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace dv = dosator::verification;

TEST(LiggghtsVerify, MissingProgramSaysToInstallThePackage) {
  for (const char* name : {"no-such-liggghts-program", "/nonexistent/liggghts"}) {
    try {
      dv::find_liggghts(name);
      ADD_FAILURE() << name;
    } catch (const dosator::InputError&) {
      ADD_FAILURE() << "a missing LIGGGHTS is not bad input (exit 1, not 2)";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("apt-get install liggghts"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  dv::LiggghtsVerifyRequest r;
  r.program = "no-such-liggghts-program";
  r.cases = "^hertz_bounce_wall$";
  EXPECT_THROW(dv::verify_with_liggghts(r), std::runtime_error);
}

TEST(LiggghtsVerify, BadSelectionOrWorkFolderIsInputError) {
  dv::LiggghtsVerifyRequest r;
  r.program = "no-such-liggghts-program"; // the input is checked before LIGGGHTS is looked for
  r.cases = "([";
  EXPECT_THROW(dv::verify_with_liggghts(r), dosator::InputError);
  r.cases = "^no_such_case$";
  EXPECT_THROW(dv::verify_with_liggghts(r), dosator::InputError);
  r.cases = "hertz_bounce_wall";
  r.work = "/tmp/a folder with spaces";
  EXPECT_THROW(dv::verify_with_liggghts(r), dosator::InputError);
}
