#!/usr/bin/env bash
# Builds, on this machine, what the GPU machine runs, and packs it with the
# shared libraries that machine lacks, for `tools/gpu_validate.sh --prebuilt`.
# The GPU machine has CUDA but none of our Debian packages, and OpenImageIO's
# ~260 libraries are more than can be carried, so this build leaves
# OpenImageIO out (images are written as .pfm or .png there).
#
#   tools/gpu_bundle.sh [build-dir]    default build-gpuoff; writes .gpu/carry.tar.xz
#
# Then, on the device: tar xJf .gpu/carry.tar.xz -C .gpu && tools/gpu_validate.sh --prebuilt .gpu/carry
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build="${1:-build-gpuoff}"

# --as-needed drops the libraries a binary does not use (OpenImageIO's
# absence aside, Embree's and TBB's dependants); fmt and spdlog are kept
# explicitly because ld drops them when they come before their first user.
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPENUMBRA_CUDA=ON -DCMAKE_CUDA_ARCHITECTURES=90 \
  -DPENUMBRA_OPENIMAGEIO=OFF -DPENUMBRA_BUILD_BENCHMARKS=OFF \
  -DCMAKE_EXE_LINKER_FLAGS="-Wl,--as-needed -Wl,--push-state,--no-as-needed -lfmt -lspdlog -Wl,--pop-state" >/dev/null
ninja -C "$build" penumbra cuda_tests gpu_validate wavefront_bench

stage=.gpu/carry
rm -rf "$stage"
mkdir -p "$stage/bin" "$stage/lib"
cp "$build/tools/penumbra" "$build/tests/cuda_tests" "$build/tools/gpu_validate" "$build/tools/wavefront_bench" "$stage/bin/"
# The tests find scenes/ through the source path compiled into them.
echo "$root" > "$stage/source_dir"
# Everything the binaries load except the C library family, which the GPU
# machine has (newer), the CUDA driver, which must be the machine's own, and
# cuBLAS and NCCL, which its Python packages hold (0.5 GB, too big to carry).
for binary in "$stage"/bin/*; do
  ldd "$binary" | awk '/=>/ {print $3}'
done | sort -u | grep -v -E '/(libc|libm|libpthread|libdl|librt|libgcc_s|libcuda|libcublas|libcublasLt|libnccl)\.so|ld-linux' |
  while read -r lib; do cp -L "$lib" "$stage/lib/"; done
tar cJf .gpu/carry.tar.xz -C .gpu carry
echo "bundle: $(du -h .gpu/carry.tar.xz | cut -f1) ($(ls "$stage/lib" | wc -l) libraries: $(ls "$stage/lib" | tr '\n' ' '))"
