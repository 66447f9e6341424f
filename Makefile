# The two commands of the README, over CMake:
#   make run   installs what is missing, builds, and runs the main job (the paper's case studies)
#   make test  installs what is missing, builds, and runs the whole suite (also under ASan+UBSan,
#              the fuzz targets over their corpus, and a check of the Debian package)
#   make package  builds the Debian packages build/<package>_<version>_<arch>.deb (cmake/ftforcePackage.cmake)
#   make gallery  redraws every figure of docs/gallery.md into docs/images (examples/python)
#   make figure-baselines  rewrites the baseline images of tests/python/test_plot.py, on purpose
BUILD      ?= build
BUILD_SAN  ?= build-sanitize
BUILD_FUZZ ?= build-fuzz
JOBS       ?= $(shell nproc)
# Debian packages the build needs, by name (see README "Dependencies").
DEPS := cmake make g++ clang libclang-rt-14-dev libeigen3-dev liburdfdom-dev libyaml-cpp-dev \
        nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev libmujoco-dev \
        dpkg-dev file pkgconf \
        python3-dev pybind11-dev python3-numpy python3-pandas python3-matplotlib python3-pytest python3-hypothesis \
        python3-distributed
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps build run test test-fast test-sanitize test-fuzz test-package package bench clean gallery \
        figure-baselines

all: build

# Idempotent: asks dpkg which packages are missing and installs only those.
deps:
	@missing=$$(for p in $(DEPS); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed$$' || echo $$p; \
	done); \
	if [ -n "$$missing" ]; then \
	  echo "ftforce: installing missing Debian packages:" $$missing; \
	  $(SUDO) apt-get update && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y --no-install-recommends $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/ftforce paper

test-fast: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The suite again under AddressSanitizer + UndefinedBehaviorSanitizer (fewer random cases:
# the property tests read FTFORCE_CASES_SCALE). Without the shared library: the tests link the
# static one, and the consumer tests that use the shared one do not run in this build.
test-sanitize: deps
	cmake -S . -B $(BUILD_SAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
	  -DFTFORCE_SANITIZE=ON -DFTFORCE_EIGEN_NO_MALLOC=ON -DFTFORCE_BUILD_BENCH=OFF \
	  -DFTFORCE_BUILD_PYTHON=OFF -DFTFORCE_BUILD_SHARED=OFF
	cmake --build $(BUILD_SAN) -j $(JOBS)
	cd $(BUILD_SAN) && FTFORCE_CASES_SCALE=0.1 ctest --output-on-failure -j $(JOBS)

# (The sanitizer build keeps assertions on, -O1 without NDEBUG, so that Eigen's index checks
# and its EIGEN_RUNTIME_NO_MALLOC guard on the solve path are live.)
# libFuzzer targets (clang), run over their seed corpus only: seconds, not minutes.
test-fuzz: deps
	CXX=clang++ cmake -S . -B $(BUILD_FUZZ) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFTFORCE_BUILD_FUZZ=ON \
	  -DFTFORCE_BUILD_TESTS=OFF -DFTFORCE_BUILD_BENCH=OFF -DFTFORCE_BUILD_PYTHON=OFF -DFTFORCE_BUILD_SHARED=OFF
	cmake --build $(BUILD_FUZZ) -j $(JOBS)
	cmake --build $(BUILD_FUZZ) --target fuzz-smoke

# The .debs (CPack, one per component), then their contents, their Depends, and the CLI,
# Python and a find_package build, extracted into a temporary folder: nothing is installed.
package: build
	rm -f $(BUILD)/*.deb
	cmake --build $(BUILD) --target package

test-package: package
	bash tests/package/check_deb.sh $(BUILD)/*.deb

test: test-fast test-package test-sanitize test-fuzz

# The figures of docs/gallery.md, each drawn by its script in examples/python (the scripts that
# write no picture print only). Debian's python3, the package built in $(BUILD).
GALLERY := 03_fault_map.py 04_arm_drawing.py 05_distributed_sweep.py 06_simulation_timeline.py \
           07_fault_ranking.py 08_path_profile.py 09_cartesian_line.py
gallery: build
	for script in $(GALLERY); do \
	  PYTHONPATH=$(BUILD)/python MPLBACKEND=Agg /usr/bin/python3 examples/python/$$script docs/images || exit 1; \
	done

# After a change to a figure that is meant: look at the new images before committing them.
figure-baselines: build
	FTFORCE_REGENERATE_BASELINES=1 PYTHONPATH=$(BUILD)/python MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1 \
	  FTFORCE_CLI=$(BUILD)/ftforce /usr/bin/python3 -m pytest tests/python/test_plot.py -q -p no:cacheprovider -k baseline

bench: build
	./$(BUILD)/bench/ftforce_bench --benchmark_repetitions=5

clean:
	rm -rf $(BUILD) $(BUILD_SAN) $(BUILD_FUZZ)
