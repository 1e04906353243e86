// CanSocket without a CAN-capable kernel: configuration checks, filter masks, error messages, and
// the error opening a socket gives on this machine. Real sockets on vcan: vcan_socket.cpp.
#include "bridges/socketcan/can_socket.hpp"

#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <stdexcept>
#include <string>
#include <vector>

namespace plans::socketcan {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(CheckInterfaceName, AcceptsLinuxNames) {
  for (const char* name : {"can0", "vcan0", "a", "can-bus_1.2", "fifteen_chars_x"})
    EXPECT_NO_THROW(check_interface_name(name)) << name;
}

TEST(CheckInterfaceName, RejectsWhatLinuxRejectsWithTheReason) {
  EXPECT_THAT([] { check_interface_name(""); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("CAN interface name is empty")));
  EXPECT_THAT([] { check_interface_name("sixteen_chars_xx"); },
              ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("'sixteen_chars_xx'"),
                                                         HasSubstr("is 16 characters long"),
                                                         HasSubstr("at most 15"))));
  EXPECT_THAT([] { check_interface_name(".."); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not a valid network interface name")));
  EXPECT_THAT([] { check_interface_name("can/0"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("contains '/' at position 4")));
  EXPECT_THAT([] { check_interface_name("can:0"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("contains ':' at position 4")));
  EXPECT_THAT([] { check_interface_name("can 0"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("contains a space at position 4")));
  EXPECT_THAT([] { check_interface_name("can\t0"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("contains the byte 0x09")));
}

TEST(CheckSocketConfig, FilterIdsMustFitTheirFormat) {
  EXPECT_NO_THROW(check_socket_config({"can0", {{0x000}, {0x7FF}, {0x1FFFFFFF, true}}, 0}));
  EXPECT_THAT([] { check_socket_config({"can0", {{0x300}, {0x800}}, 0}); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("0x800 is not an 11-bit identifier"), HasSubstr("0x000-0x7FF"))));
  EXPECT_THAT([] { check_socket_config({"can0", {{0x20000000, true}}, 0}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("0x20000000 (extended) is not a 29-bit")));
}

TEST(CheckSocketConfig, TooManyIdsAndNegativeBuffer) {
  SocketConfig many{"can0", std::vector<FilterId>(kMaxFilterIds + 1, FilterId{0x300}), 0};
  EXPECT_THAT([&] { check_socket_config(many); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("513 IDs configured")));
  many.ids.pop_back();
  EXPECT_NO_THROW(check_socket_config(many));
  EXPECT_THAT([] { check_socket_config({"can0", {}, -1}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("receive buffer size for 'can0' is -1")));
}

// The kernel's CAN_RAW_FILTER match (net/can/af_can.c): (frame id & mask) == (filter id & mask).
bool passes(const can_filter& f, canid_t frame_id) { return (frame_id & f.can_mask) == (f.can_id & f.can_mask); }

TEST(KernelFilters, StandardIdMatchesExactlyThatStandardId) {
  const std::vector<can_filter> f = kernel_filters(std::vector<FilterId>{{0x300}});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_TRUE(passes(f[0], 0x300));
  EXPECT_TRUE(passes(f[0], 0x300 | CAN_RTR_FLAG));
  EXPECT_FALSE(passes(f[0], 0x301));
  EXPECT_FALSE(passes(f[0], 0x700));
  EXPECT_FALSE(passes(f[0], 0x300 | CAN_EFF_FLAG));
}

TEST(KernelFilters, ExtendedIdMatchesExactlyThatExtendedId) {
  const std::vector<can_filter> f = kernel_filters(std::vector<FilterId>{{0x18FEF100, true}, {0x305}});
  ASSERT_EQ(f.size(), 2u);
  EXPECT_TRUE(passes(f[0], 0x18FEF100 | CAN_EFF_FLAG));
  EXPECT_FALSE(passes(f[0], 0x18FEF101 | CAN_EFF_FLAG));
  EXPECT_FALSE(passes(f[0], 0x100));  // the standard ID with the same low bits
  EXPECT_TRUE(passes(f[1], 0x305));
}

TEST(SocketErrorMessage, NoCanSupportPointsAtTheUmlHarness) {
  const std::string m = socket_error_message(SocketStep::create, EAFNOSUPPORT, "vcan0");
  EXPECT_THAT(m, HasSubstr("CAN interface 'vcan0': "));
  EXPECT_THAT(m, HasSubstr("this kernel has no CAN support (try the UML harness"));
  EXPECT_THAT(m, HasSubstr("tests/uml/run-in-uml"));
  EXPECT_THAT(m, HasSubstr("(EAFNOSUPPORT)"));
}

TEST(SocketErrorMessage, SaysWhatEachErrnoMeansAtEachStep) {
  EXPECT_THAT(socket_error_message(SocketStep::create, EPROTONOSUPPORT, "can0"),
              HasSubstr("no raw CAN protocol (load the can-raw module)"));
  EXPECT_THAT(socket_error_message(SocketStep::find_interface, ENODEV, "vcan9"),
              AllOf(HasSubstr("'vcan9': no such network interface"),
                    HasSubstr("ip link add dev vcan9 type vcan"), HasSubstr("No such device (ENODEV)")));
  EXPECT_THAT(socket_error_message(SocketStep::bind, ENODEV, "lo"),
              AllOf(HasSubstr("'lo'"), HasSubstr("not a CAN interface")));
  EXPECT_THAT(socket_error_message(SocketStep::check_up, ENETDOWN, "vcan1"),
              AllOf(HasSubstr("the interface is down (bring it up: ip link set vcan1 up)"),
                    HasSubstr("(ENETDOWN)")));
  EXPECT_THAT(socket_error_message(SocketStep::receive, ENETDOWN, "can0"), HasSubstr("went down"));
  EXPECT_THAT(socket_error_message(SocketStep::receive, ENODEV, "can0"), HasSubstr("disappeared"));
  EXPECT_THAT(socket_error_message(SocketStep::configure, ENOMEM, "can0"),
              AllOf(HasSubstr("cannot configure"), HasSubstr("(ENOMEM)")));
  EXPECT_THAT(socket_error_message(SocketStep::receive, 99999, "can0"), HasSubstr("(errno 99999)"));
}

TEST(SocketError, IsASystemErrorWithTheErrnoAndTheMessage) {
  try {
    throw SocketError(SocketStep::find_interface, ENODEV, "vcan9");
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::error_code(ENODEV, std::generic_category()));
    EXPECT_EQ(std::string(e.what()), socket_error_message(SocketStep::find_interface, ENODEV, "vcan9"));
    const auto* s = dynamic_cast<const SocketError*>(&e);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->step(), SocketStep::find_interface);
  }
}

TEST(CanSocket, BadConfigIsRejectedBeforeAnySocketIsOpened) {
  EXPECT_THROW(CanSocket(SocketConfig{"much_too_long_name0", {}, 0}), std::invalid_argument);
  EXPECT_THROW(CanSocket(SocketConfig{"vcan0", {{0x900}}, 0}), std::invalid_argument);
}

// Whatever this kernel is, opening must fail with a message that says why: on a kernel without CAN
// (the build machines) the UML hint, on one with CAN the missing interface.
TEST(CanSocket, OpeningReportsWhyItFailsOnThisKernel) {
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  const int probe_errno = errno;
  if (probe >= 0) ::close(probe);
  try {
    const CanSocket s(SocketConfig{"plansnone0", {}, 0});
    FAIL() << "opened a CAN socket on an interface that does not exist";
  } catch (const SocketError& e) {
    if (probe < 0) {
      EXPECT_EQ(e.code().value(), probe_errno);
      EXPECT_EQ(e.step(), SocketStep::create);
      if (probe_errno == EAFNOSUPPORT) {
        EXPECT_THAT(e.what(), HasSubstr("this kernel has no CAN support (try the UML harness"));
      }
    } else {
      EXPECT_EQ(e.code().value(), ENODEV);
      EXPECT_EQ(e.step(), SocketStep::find_interface);
      EXPECT_THAT(e.what(), HasSubstr("'plansnone0': no such network interface"));
    }
  }
}

}  // namespace
}  // namespace plans::socketcan
