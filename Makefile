# pdmls front door (provisional: grows with the studies)
BUILD ?= build
JOBS ?= 2
.PHONY: build test clean
build:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
clean:
	rm -rf $(BUILD)
