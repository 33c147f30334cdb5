#!/usr/bin/env bash
# Installs the Debian 12 packages ris needs to build, test and run. Idempotent: packages already present are
# left alone and nothing is fetched when all are installed. Works as root, and through sudo otherwise.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev            # linear algebra
  libopencv-dev            # 2D vision, images and figures
  opencv-doc               # real photographs (examples/data) the vision tests segment
  libpcl-dev               # 3D vision: point clouds
  libpagmo-dev             # evolutionary computation (object reconstruction)
  libmujoco-dev libqhull-dev                    # the simulated world (MuJoCo 2.2; its CMake config needs qhull)
  libegl-dev libegl-mesa0 libgl1-mesa-dri       # offscreen rendering through EGL on Mesa, headless
  libglfw3-dev                                  # the optional viewer window (ris sim ... --view)
  libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us   # speech in (PocketSphinx 0.8, en-us model)
  espeak-ng libespeak-ng-dev                    # speech out
  flite festival festvox-kallpc16k festvox-us-slt-hts  # other voices, for the person in the speech figures
  pocketsphinx-testdata                         # recorded human speech with grammars and transcripts
  sphinxtrain sphinxbase-utils pocketsphinx     # enrollment: the model adapted to a voice (bw, map_adapt, sphinx_fe, mdef_convert)
  wordnet-base                                  # the words a person may teach by voice (colours, shapes, sizes, materials)
  libasound2-dev                                # the sound card (ALSA): microphone in, replies out
  libsqlite3-dev sqlite3   # the knowledge store
  nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev  # fuzzing (scripts/run fuzz): clang, libFuzzer and the sanitizers' runtimes
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install-deps: missing packages (${missing[*]}) and neither root nor sudo is available" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -q
"${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
