# Render modes example (thesis Fig. 4.5): the synthetic dining room from 5 reference views,
# rendered from a novel view in point, line and triangle mode, next to its ground truth,
# plus a magnified detail and a shaded-components render.
#   make BIN=<folder of ibr tools> OUT=<output folder>
BIN ?= ../../build/tools
OUT ?= out
HERE := $(dir $(abspath $(lastword $(MAKEFILE_LIST))))

RENDERS := $(OUT)/point.png $(OUT)/line.png $(OUT)/triangle.png $(OUT)/truth.png \
           $(OUT)/magnified.png $(OUT)/components.png $(OUT)/triangle.exr

all: $(RENDERS)

$(OUT)/dining/scene.json:
	$(BIN)/ibr-synth dining -o $(OUT)/dining --views 5 --size 640x480

$(OUT)/%.png: $(OUT)/dining/scene.json
	$(BIN)/ibr-render -s $< --camera $(HERE)novel.json --mode $* -o $@ --stats

$(OUT)/truth.png:
	mkdir -p $(OUT)
	$(BIN)/ibr-synth dining --render $(HERE)novel.json -o $@

# The teapot's lid, magnified 4 times (thesis §3.10).
$(OUT)/magnified.png: $(OUT)/dining/scene.json
	$(BIN)/ibr-render -s $< --camera $(HERE)novel.json --magnify 425,205 --zoom 4 --size 320x240 -o $@

# One hue per reference (thesis §3.4): which reference each pixel came from.
$(OUT)/components.png: $(OUT)/dining/scene.json
	$(BIN)/ibr-render -s $< --camera $(HERE)novel.json --shade-components -o $@

$(OUT)/triangle.exr: $(OUT)/dining/scene.json
	$(BIN)/ibr-render -s $< --camera $(HERE)novel.json --aov Z,component,source -o $@

clean:
	rm -rf $(OUT)

.PHONY: all clean
