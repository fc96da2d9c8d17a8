#!/usr/bin/env bash
# Makes everything DDS Security needs for mqa in OUT_DIR (openssl only):
#
#   deploy/security/make_certs.sh OUT_DIR [NAME...]
#
#   OUT_DIR/ca.key.pem               the CA's private key (keep it off the nodes)
#   OUT_DIR/identity_ca.cert.pem     the CA certificate (ECDSA P-256, self-signed)
#   OUT_DIR/permissions_ca.cert.pem  the same CA, as the permissions CA
#   OUT_DIR/NAME.cert.pem            one certificate per identity, subject CN=NAME,O=mqa
#   OUT_DIR/NAME.key.pem             its private key (mode 600)
#   OUT_DIR/governance.p7s           deploy/security/governance.xml, signed (S/MIME)
#   OUT_DIR/permissions.p7s          one grant per NAME (permissions_grant.xml), signed
#   OUT_DIR/NAME.permissions.p7s     NAME's grant alone, signed (what NAME uses: a small
#                                    authentication handshake)
#
# NAMEs default to the six components and "default" (what the CLI and any
# participant without its own certificate use): sim ur_driver perception
# graph_store planner qa default. A participant picks OUT_DIR/<its name>.cert.pem,
# else default.cert.pem (components/common/dds/security.h).
#
# Use it: MQA_DDS_SECURITY_DIR=OUT_DIR mqa launch deploy/launch/local.yaml
#     or: dds: {security: {dir: OUT_DIR}} in a component config.
#
# Environment: MQA_CERT_DAYS (validity, default 365), MQA_CERT_DOMAINS ("MIN-MAX",
# default 0-232), MQA_CERT_TOPICS (topic pattern granted, default "rt/*"),
# MQA_CERT_CA_NAME (the CA's CN, default "mqa CA"). OUT_DIR must not be inside a
# git work tree unless git ignores it (deploy/security/certs/ is ignored), so no
# private key is ever committed. An existing CA in OUT_DIR is reused, so more
# identities can be added later.
set -euo pipefail

if [ $# -lt 1 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
  sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'
  exit 2
fi
out=$1
shift
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(sim ur_driver perception graph_store planner qa default)
here=$(cd "$(dirname "$0")" && pwd)
days=${MQA_CERT_DAYS:-365}
domains=${MQA_CERT_DOMAINS:-0-232}
topics=${MQA_CERT_TOPICS:-rt/*}
ca_name=${MQA_CERT_CA_NAME:-mqa CA}
domain_min=${domains%-*}
domain_max=${domains#*-}

for name in "${names[@]}"; do
  if ! [[ $name =~ ^[A-Za-z0-9_.-]+$ ]]; then
    echo "make_certs.sh: identity name '$name': use letters, digits, _ . - only" >&2
    exit 2
  fi
done
command -v openssl >/dev/null || { echo "make_certs.sh: openssl not found" >&2; exit 1; }

made_out=false
[ -d "$out" ] || made_out=true
mkdir -p "$out"
out=$(cd "$out" && pwd)
# Never inside a work tree unless ignored: private keys must not be committable.
if top=$(git -C "$out" rev-parse --show-toplevel 2>/dev/null); then
  if ! git -C "$top" check-ignore -q "$out/probe.key.pem"; then
    echo "make_certs.sh: $out is inside the git work tree $top and not ignored;" \
      "use a directory outside it or deploy/security/certs/" >&2
    if $made_out; then rmdir "$out"; fi
    exit 1
  fi
fi
umask 077
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

ca_key=$out/ca.key.pem
ca_cert=$out/identity_ca.cert.pem
if [ ! -s "$ca_key" ] || [ ! -s "$ca_cert" ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca_key" 2>/dev/null
  openssl req -x509 -new -key "$ca_key" -sha256 -days "$days" -subj "/O=mqa/CN=$ca_name" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$ca_cert"
fi
cp "$ca_cert" "$out/permissions_ca.cert.pem"

not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
fill() {
  sed -e "s|@DOMAIN_MIN@|$domain_min|g" -e "s|@DOMAIN_MAX@|$domain_max|g" \
    -e "s|@NOT_BEFORE@|$not_before|g" -e "s|@NOT_AFTER@|$not_after|g" -e "s|@TOPICS@|$topics|g" "$@"
}

# Identities: a key and a certificate signed by the CA for each name.
for name in "${names[@]}"; do
  key=$out/$name.key.pem
  openssl ecparam -name prime256v1 -genkey -noout -out "$key" 2>/dev/null
  openssl req -new -key "$key" -subj "/O=mqa/CN=$name" -out "$tmp/$name.csr"
  openssl x509 -req -in "$tmp/$name.csr" -CA "$ca_cert" -CAkey "$ca_key" -CAcreateserial \
    -CAserial "$tmp/ca.srl" -sha256 -days "$days" -out "$out/$name.cert.pem" 2>/dev/null
  chmod 644 "$out/$name.cert.pem"
done

# Every identity's grant: those of earlier runs (kept in grants/) and these.
mkdir -p "$out/grants"
for name in "${names[@]}"; do
  fill -e "s|@NAME@|$name|g" -e "s|@SUBJECT@|CN=$name,O=mqa|g" "$here/permissions_grant.xml" \
    >"$out/grants/$name.xml"
done
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
  echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
  echo '  <permissions>'
  cat "$out"/grants/*.xml
  echo '  </permissions>'
  echo '</dds>'
} >"$tmp/permissions.xml"
fill "$here/governance.xml" >"$tmp/governance.xml"
for doc in governance permissions; do
  openssl smime -sign -in "$tmp/$doc.xml" -text -out "$out/$doc.p7s" \
    -signer "$out/permissions_ca.cert.pem" -inkey "$ca_key"
  cp "$tmp/$doc.xml" "$out/$doc.xml"
done
# Each identity's grant alone, signed: a participant sends its permissions in the
# authentication handshake, one message Fast DDS cannot fragment, so the small one
# is what it uses (security.h).
for name in "${names[@]}"; do
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    cat "$out/grants/$name.xml"
    echo '  </permissions>'
    echo '</dds>'
  } >"$tmp/$name.permissions.xml"
  openssl smime -sign -in "$tmp/$name.permissions.xml" -text -out "$out/$name.permissions.p7s" \
    -signer "$out/permissions_ca.cert.pem" -inkey "$ca_key"
done
chmod 644 "$out"/*.cert.pem "$out"/*.p7s "$out"/*.xml
echo "make_certs.sh: CA, ${#names[@]} identities (${names[*]}), governance and permissions in $out"
