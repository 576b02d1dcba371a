// Shared checks for the C++ wrapper tests: every check prints one line and
// failures are counted (`checks`, `failures`); EXPECT_THROW runs a statement
// that must throw tessera::Error with the wanted status and a message that
// names `needle` and equals tsr_last_error_message().
#ifndef TESSERA_TEST_WRAPPER_CHECKS_HPP
#define TESSERA_TEST_WRAPPER_CHECKS_HPP

#include <tessera.hpp>

#include <cstdio>
#include <exception>
#include <string>

namespace {

int checks = 0;
int failures = 0;

void report(bool ok, int line, const char* what, const std::string& detail = std::string()) {
    ++checks;
    if (!ok) {
        ++failures;
    }
    std::printf("[%s] line %d: %s%s%s\n", ok ? "ok" : "FAIL", line, what, detail.empty() ? "" : " -- ",
                detail.c_str());
}

#define CHECK(cond) report((cond), __LINE__, #cond)

// Runs `body`, which must throw tessera::Error with status `want` and a
// message containing `needle` that equals tsr_last_error_message().
template <class F>
void expect_throw(F body, tsr_status want, const char* needle, const char* what, int line) {
    try {
        body();
        report(false, line, what, "did not throw");
    } catch (const tessera::Error& e) {
        const std::string msg = e.what();
        const bool ok = e.status() == want && !msg.empty() && msg.find(needle) != std::string::npos &&
                        msg == tsr_last_error_message();
        report(ok, line, what, std::string(e.status_name()) + ": " + msg + " (must mention \"" + needle + "\")");
    } catch (const std::exception& e) {
        report(false, line, what, std::string("wrong exception type: ") + e.what());
    }
}

#define EXPECT_THROW(stmt, want, needle) expect_throw([&]() { stmt; }, (want), (needle), #stmt, __LINE__)

}  // namespace

#endif
