# vidx — the two commands a new user needs (Debian 12, as root):
#   make demo   install, build, fetch real footage, index it into vidx.db, show what was found
#   make test   install, build, run the whole test suite
BUILD ?= build
JOBS ?= 2
VIDX = $(BUILD)/cli/vidx
DEMO_VIDEO = data/vtest.avi

.PHONY: all deps build demo test sanitize bench clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	@cmake --build $(BUILD) -j$(JOBS)

$(DEMO_VIDEO):
	@scripts/fetch-vtest.sh $(DEMO_VIDEO)

demo: build $(DEMO_VIDEO)
	@scripts/demo.sh $(VIDX) $(DEMO_VIDEO)

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# ASan + UBSan (with float-cast-overflow) build of everything, then the fast
# tests (all but the real_data label). Takes about an hour on two cores
# (docs/reliability.md).
SANITIZE_BUILD ?= build-asan
sanitize: deps
	@cmake -S . -B $(SANITIZE_BUILD) -DVIDX_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVIDX_BUILD_BENCH=OFF >/dev/null
	@cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j$(JOBS) -LE real_data

# make bench [VIDEO=...] [LONG=5,20,45]: the stages on one core (taskset), then
# pipelined on every core with --jobs 2 against --jobs 1, the 1440x1080 copy
# against the original (wall time, peak memory) and, with LONG, the video
# concatenated that many times (peak memory against length; 45 is an hour).
PETS = ../shared/data/pets09-s2l1
BENCH_VIDEO = $(if $(VIDEO),$(VIDEO),$(PETS)/vtest.avi)
BENCH_CAMERA = $(if $(wildcard $(PETS)/calibration/View_001.xml),--camera $(PETS)/calibration/View_001.xml)
bench: build
	@scripts/make-variants.sh $(BUILD)/variants $(PETS) 1440x1080 >/dev/null
	@echo "== one core (taskset -c 0)"
	@taskset -c 0 $(BUILD)/bench/bench_index $(BENCH_VIDEO) --repeat 3 $(BENCH_CAMERA) --jobs-videos 0
	@echo "== every core"
	@$(BUILD)/bench/bench_index $(BENCH_VIDEO) --repeat 3 $(BENCH_CAMERA) --jobs-videos 4 \
	  --large $(BUILD)/variants/1440x1080.mp4 $(if $(LONG),--long $(LONG))
	@$(BUILD)/bench/bench_search --segments 1000000
	@$(BUILD)/bench/bench_places --hours 1000
	@$(BUILD)/bench/bench_merge --shards 100 --segments 1000000

clean:
	rm -rf $(BUILD)
