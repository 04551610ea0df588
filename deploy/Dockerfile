# One image for every MagDot service: Debian 12, the project's own set-up
# (Debian packages only), a Release build. Build from the repository root:
#   docker build -f deploy/Dockerfile -t magdot .
FROM debian:12
WORKDIR /magdot
COPY . .
RUN bash scripts/bootstrap.sh build && rm -rf /var/lib/apt/lists/*
ENV PATH=/magdot/build/bin:$PATH
# Containers share a kernel but not /dev/shm: the services talk over UDP.
ENV MAGDOT_TRANSPORT=udp
CMD ["magdot", "--help"]
