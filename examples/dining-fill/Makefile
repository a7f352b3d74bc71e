# Remove the teapot from the dining room and fill what it hid (ibr-fill, docs/design.md §6.11):
# select it once in the main view and cut it from every reference (ibr-cut --whole), fill the
# removal with real pixels only and in full, and render each state as an orbit about the table,
# the teapot's place in the middle. The cut leaves a hole in the table where the teapot stood;
# the fill continues the table, the same in every frame.
#   make BIN=<folder of ibr tools> OUT=<output folder>
BIN ?= ../../build/tools
OUT ?= out
S = $(OUT)/dining/scene.json
# The teapot in the main view (reference 0 of the arc capture), a polygon in display pixels.
TEAPOT = 237.5,219.5;241.5,204.5;248.5,188.5;275.5,173.5;306.5,165.5;327.5,204.5;331.5,229.5;323.5,241.5;304.5,253.5;284.5,256.5;265.5,254.5;248.5,245.5;237.5,230.5
STATES = cut real filled

all: $(foreach s,$(STATES),$(OUT)/$(s).png $(OUT)/orbit-$(s)/frame_00007.png) $(OUT)/filled.txt

$(S):
	$(BIN)/ibr-synth dining -o $(OUT)/dining --views 5 --layout arc --size 640x480 -q

$(OUT)/cut.json: $(S)
	$(BIN)/ibr-cut -s $(S) --whole --polygon "$(TEAPOT)" -o $@

# Real pixels only: what the other references photographed behind the teapot.
$(OUT)/real.json: $(OUT)/cut.json
	$(BIN)/ibr-fill -s $(S) -i $< --no-inpaint -o $@ -q

# The full fill; its line on stderr says how many pixels came from other references, how many
# were carried from another reference's fill, how many inpainted.
$(OUT)/filled.json: $(OUT)/cut.json
	$(BIN)/ibr-fill -s $(S) -i $< -o $@

# The filled state's layers, with the filled pixels per reference.
$(OUT)/filled.txt: $(OUT)/filled.json
	$(BIN)/ibr-info -s $(S) -i $< > $@
	cat $@

$(OUT)/orbit.json: $(S)
	$(BIN)/ibr-view -s $(S) -o $@ path orbit --frames 8 --sweep -40,40 --elevation 10

$(OUT)/%.png: $(OUT)/%.json
	$(BIN)/ibr-render -s $(S) -i $< --from-ref ref1 -o $@

$(OUT)/orbit-%/frame_00007.png: $(OUT)/%.json $(OUT)/orbit.json
	mkdir -p $(OUT)/orbit-$*
	$(BIN)/ibr-render -s $(S) -i $< --path $(OUT)/orbit.json -o '$(OUT)/orbit-$*/frame_%05d.png' -q

clean:
	rm -rf $(OUT)
