// DDS Security for every Sightline participant (docs/reliability.md, "Security"): an enclave
// directory in the SROS2 layout, from --security DIR or the SROS2 environment, checked with
// OpenSSL before any participant exists, so a bad file stops the tool at start (exit 2, naming
// the file and the reason) instead of leaving it unsecured or silently unmatched.
#pragma once

#include <optional>
#include <string>

namespace sightline::net {

// The six files of an enclave, and who its certificate says it is.
struct SecurityEnclave {
  std::string dir;
  std::string identity_ca, cert, key, permissions_ca, governance, permissions;  // absolute paths
  std::string subject;  // the certificate's subject, RFC 2253 ("CN=commander,O=Sightline")
};

// `flag_dir` (--security) if given, else the SROS2 environment: ROS_SECURITY_ENABLE=true with
// ROS_SECURITY_KEYSTORE and ROS_SECURITY_ENCLAVE_OVERRIDE or ROS_SECURITY_ENCLAVE (the enclave
// path under KEYSTORE/enclaves/). nullopt: no security asked for. `problem` gets the message
// (naming the file, the variable or the flag, and the reason) when the enclave cannot be used;
// with ROS_SECURITY_STRATEGY=Enforce a missing enclave is such a problem, otherwise the
// environment's enclave is only used when it exists (as rcl does with Permissive).
std::optional<SecurityEnclave> resolve_security(const std::string& flag_dir, std::string& problem);

// Checks an enclave as the builtin plugins will, with reasons a person can act on: every file
// there and readable; cert.pem signed by identity_ca.cert.pem and within its validity; key.pem
// the key of cert.pem; governance.p7s and permissions.p7s signed by permissions_ca.cert.pem.
// "" if usable, else the message. Fills e.subject.
std::string check_enclave(SecurityEnclave& e);

struct DdsOptions;
// Resolves o.security_dir (or the environment) and checks it into o.security; "" or the message.
// Every tool calls it after parsing its flags and exits 2 on a message.
std::string prepare_security(DdsOptions& o);

}  // namespace sightline::net
