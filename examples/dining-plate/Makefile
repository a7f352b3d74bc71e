# The thesis' Fig. 3.3 and Fig. 5.13 on the synthetic dining room: cut the lower-right plate;
# copy another plate, paste it, move it onto the table where the cut one was; combine; render
# from a new viewpoint. Every step is one tool reading and writing a state.
#   make BIN=<folder of ibr tools> OUT=<output folder>
BIN ?= ../../build/tools
OUT ?= out
HERE := $(dir $(abspath $(lastword $(MAKEFILE_LIST))))
S = $(OUT)/dining/scene.json
NOVEL = $(HERE)../render-modes/novel.json

all: $(OUT)/before.png $(OUT)/cut.png $(OUT)/moved.png $(OUT)/combined-novel.png $(OUT)/layers.txt

$(S):
	$(BIN)/ibr-synth dining -o $(OUT)/dining --views 5 --size 640x480

# In the main view (reference 0's camera) plate0 is the lower-right plate, plate1 the
# lower-left one (ellipses around them, in display pixels).
$(OUT)/cut.json: $(S)
	$(BIN)/ibr-cut -s $(S) --ellipse 458.5,311,42,19 -o $@ --save-selection $(OUT)/cut-selection.png

$(OUT)/copied.json: $(OUT)/cut.json
	$(BIN)/ibr-cut -s $(S) -i $< --ellipse 194,311,42,19 --copy -o $@

# Paste (nothing moves), then slide the copy 0.95 m to the right in the main view's axes:
# onto the table where plate0 was. A pipe: no intermediate file.
$(OUT)/moved.json: $(OUT)/copied.json
	$(BIN)/ibr-paste -s $(S) -i $< --name plate-copy -o - | \
	  $(BIN)/ibr-layer -s $(S) -i - -o $@ move --translate 0.95,0,0

$(OUT)/combined.json: $(OUT)/moved.json
	$(BIN)/ibr-layer -s $(S) -i $< -o $@ combine 0 1

$(OUT)/before.png: $(S)
	$(BIN)/ibr-render -s $(S) -o $@

$(OUT)/cut.png: $(OUT)/cut.json
	$(BIN)/ibr-render -s $(S) -i $< -o $@

$(OUT)/moved.png: $(OUT)/moved.json
	$(BIN)/ibr-render -s $(S) -i $< -o $@

$(OUT)/combined-novel.png: $(OUT)/combined.json
	$(BIN)/ibr-render -s $(S) -i $< --camera $(NOVEL) -o $@

$(OUT)/layers.txt: $(OUT)/combined.json
	$(BIN)/ibr-layer -s $(S) -i $< list > $@
	cat $@

clean:
	rm -rf $(OUT)

.PHONY: all clean
