// DDS Security for stride::bus: the files of one participant's identity, where they come from, and
// their check before a vendor sees them. docs/security.md tells how to deploy it.
//
// A secure participant uses the three builtin plugins of the OMG DDS Security 1.1 specification, on
// both vendors: authentication with PKI-DH (X.509 certificates of one identity CA), access control
// with signed governance and permissions documents (one permissions CA), and the AES-GCM-GMAC
// cryptography the governance asks for. deploy/security/setup.sh writes a folder of such files:
//
//   DIR/identity_ca.pem  DIR/permissions_ca.pem  DIR/governance.p7s
//   DIR/<identity>/cert.pem  DIR/<identity>/key.pem  DIR/<identity>/permissions.p7s
//
// and deploy/launch.sh --secure points each service at it with $STRIDE_SECURITY_DIR (the identity
// is the service's name, $STRIDE_SERVICE). Services need no code for it: makeParticipant reads the
// environment when ParticipantOptions::security is empty.
#pragma once

#include <optional>
#include <string>

namespace stride::bus {

// The highest domain id of a secure domain: Cyclone DDS 0.10's access control refuses governance
// and permissions documents that name a domain above 230 (Fast DDS would take up to 232).
inline constexpr int kMaxSecureDomainId = 230;

// The six files of one secure participant (paths; relative paths are taken from the current
// folder).
struct SecurityFiles {
  std::string identity_ca;           // PEM X.509: the CA that signs every participant's certificate
  std::string identity_certificate;  // PEM X.509: this participant's certificate
  std::string private_key;           // PEM: its private key, not password-protected
  std::string permissions_ca;        // PEM X.509: the CA that signs governance and permissions
  std::string governance;            // S/MIME-signed governance document (the domain's rules)
  std::string permissions;           // S/MIME-signed permissions document of this identity
  std::string identity{};            // the identity's name, for messages ("plant")
};

// The files of identity `name` in a folder laid out as deploy/security/setup.sh writes it.
SecurityFiles securityFilesIn(const std::string& dir, const std::string& name);

// From the environment: $STRIDE_SECURITY_DIR and the identity $STRIDE_SECURITY_IDENTITY, else
// $STRIDE_SERVICE. nullopt when $STRIDE_SECURITY_DIR is unset or empty (an open domain). Throws
// BusError when the folder is set but no identity is named.
std::optional<SecurityFiles> securityFromEnvironment();

// Checks the files before a vendor sees them (the vendors' own messages do not name the file):
// each is readable; the certificates are PEM X.509 and the identity certificate is signed by the
// identity CA and valid now; the private key belongs to the certificate; governance and
// permissions are S/MIME documents signed by the permissions CA; the permissions grant the
// certificate's subject. Throws BusError with one line naming the file and what is wrong, e.g.
//   stride::bus: security: cannot read the private key '/s/plant/key.pem' of identity 'plant'
//   (No such file or directory)
void checkSecurityFiles(const SecurityFiles& files);

}  // namespace stride::bus
