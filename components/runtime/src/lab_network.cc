#include "lab_network.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "devre/runtime/participant.h"
#include "devre/runtime/security.h"

namespace devre {
namespace {

// "a,b,,c" -> {"a", "b", "c"}
std::vector<std::string> split_list(const char* text) {
  std::vector<std::string> out;
  const std::string list = text;
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    if (end > start) out.push_back(list.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// This machine's first IPv4 address on an interface that is up and not the loopback
// ("127.0.0.1" when there is none).
std::string lab_address() {
  std::string address = "127.0.0.1";
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return address;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET || (i->ifa_flags & IFF_UP) == 0 ||
        (i->ifa_flags & IFF_LOOPBACK) != 0) {
      continue;
    }
    char text[INET_ADDRSTRLEN] = {};
    ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
    address = text;
    break;
  }
  ::freeifaddrs(list);
  return address;
}

}  // namespace

// The lab profile's choices from the environment (docs/LAB.md):
//   DEVRE_INTERFACE=ADDR[,ADDR]  UDP on these addresses only (a machine on several networks)
//   DEVRE_PEERS=ADDR[,ADDR]      initial peers: discovery sent to these machines by unicast,
//                                for networks without multicast and without a discovery server
// Either replaces the builtin transports by a UDP transport so configured plus shared memory
// (the participants of this machine).
//
// With DDS-Security the lab discovers by unicast only (docs/SECURITY.md): with multicast
// discovery Fast DDS 2.9 left some secured endpoint pairs unmatched for good (lab_depth over
// three processes with the lab profile: every run of five; by unicast: every run matched). So a
// secured lab needs DEVRE_PEERS (or a discovery server), and its participants take their
// discovery on this machine's lab address (DEVRE_INTERFACE's first, else the first interface up
// that is not the loopback) instead of multicast.
void configure_lab_network(eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const char* interfaces = std::getenv("DEVRE_INTERFACE");
  const char* peers = std::getenv("DEVRE_PEERS");
  const bool any_interface = interfaces != nullptr && *interfaces != '\0';
  const bool any_peer = peers != nullptr && *peers != '\0';
  const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
  const bool any_server = servers != nullptr && *servers != '\0';
  if (security::settings().on() && !any_peer && !any_server) {
    throw BusError("a secured lab discovers by unicast: list the lab's machines in DEVRE_PEERS (or give "
                   "ROS_DISCOVERY_SERVER); with multicast discovery Fast DDS 2.9 leaves secured endpoints "
                   "unmatched (docs/SECURITY.md)");
  }
  if (!any_interface && !any_peer) return;
  if (any_server) {
    // Seen on the three-host test: with our own transports the clients of a discovery server
    // never meet. Refuse the mix rather than run a lab that cannot discover itself.
    throw BusError("ROS_DISCOVERY_SERVER does not combine with DEVRE_INTERFACE or DEVRE_PEERS: unset those "
                   "(with a discovery server every interface is used)");
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  if (any_interface) udp->interfaceWhiteList = split_list(interfaces);
  // An initial peer without a port is every participant id 0..maxInitialPeersRange-1 of that
  // machine (Fast DDS' default, 4, reaches too few of a site's participants).
  udp->maxInitialPeersRange = 32;
  udp->sendBufferSize = udp->receiveBufferSize = 4 * 1024 * 1024;
  qos.transport().user_transports.push_back(udp);
  qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  qos.transport().use_builtin_transports = false;
  if (!any_peer) return;
  for (const auto& address : split_list(peers)) {
    eprosima::fastrtps::rtps::Locator_t peer;
    peer.kind = LOCATOR_KIND_UDPv4;
    if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, address)) {
      throw BusError("DEVRE_PEERS: '" + address + "' is not an IPv4 address");
    }
    peer.port = 0;  // every participant id of that machine
    qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  if (security::settings().on()) {
    // A unicast metatraffic locator of our own: no multicast discovery (see above).
    eprosima::fastrtps::rtps::Locator_t here;
    here.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(here, any_interface ? split_list(interfaces).front() : lab_address());
    here.port = 0;  // the participant's own metatraffic port
    qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(here);
  }
}

}  // namespace devre
