# The MagDot image: Debian 12 with the magdot runtime package (the four
# services, the magdot tool, rigs, scenarios, profiles) and what apt pulls in
# for it; no compiler, no sources. It runs as the unprivileged user magdot.
# Built by scripts/docker_image.sh, which makes its context: the base image
# imported from debootstrap (no registry is needed) and the .deb from CPack.
ARG BASE=magdot-debian:12
FROM ${BASE}
COPY magdot_*.deb /tmp/
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends /tmp/magdot_*.deb \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*.deb /tmp/magdot_*.deb \
 && useradd --system --create-home --home-dir /home/magdot --shell /usr/sbin/nologin magdot \
 && mkdir -p /data && chown magdot /data
USER magdot
WORKDIR /data
# Containers share a kernel but not /dev/shm: the services talk over UDP.
ENV MAGDOT_TRANSPORT=udp
CMD ["magdot", "--help"]
