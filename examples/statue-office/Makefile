# The thesis' Fig. 7.6-7.7 on ibr-synth scenes: cut the statue's head; import an object (the
# teapot, cut out of its own scene) in its place, scale it and move it onto the neck; save.
# Then load the office, import the edited statue and put it on the desk; render the office
# from two viewpoints. Every step is one tool reading and writing a state; the scenes' images,
# depth maps and cameras are never touched.
#   make BIN=<folder of ibr tools> OUT=<output folder>
BIN ?= ../../build/tools
OUT ?= out
STATUE = $(OUT)/statue/scene.json
OFFICE = $(OUT)/office/scene.json
TEAPOT = $(OUT)/teapot/scene.json

all: $(OUT)/statue-headless.png $(OUT)/statue-edited.png $(OUT)/office.png \
     $(OUT)/office-statue.png $(OUT)/office-statue-side.png $(OUT)/office-state.txt

$(STATUE):
	$(BIN)/ibr-synth statue -o $(OUT)/statue --views 3 -q
$(OFFICE):
	$(BIN)/ibr-synth office -o $(OUT)/office --views 3 -q
$(TEAPOT):
	$(BIN)/ibr-synth teapot -o $(OUT)/teapot --views 2 -q

# Object masks from the ground truth of each scene's main view (its first reference camera,
# exported as a camera file): everything but the ground (and the teapot scene's wall).
$(OUT)/teapot-main.json: $(TEAPOT)
	$(BIN)/ibr-view -s $(TEAPOT) -o $@ export
$(OUT)/statue-main.json: $(STATUE)
	$(BIN)/ibr-view -s $(STATUE) -o $@ export
$(OUT)/teapot-mask.png: $(OUT)/teapot-main.json
	$(BIN)/ibr-synth teapot --render $< --without ground,wall -o $@
$(OUT)/statue-mask.png: $(OUT)/statue-main.json
	$(BIN)/ibr-synth statue --render $< --without ground -o $@

# The teapot alone: cut it, paste it as its own layer, delete the rest of its scene.
$(OUT)/teapot-only.json: $(OUT)/teapot-mask.png
	$(BIN)/ibr-cut -s $(TEAPOT) --mask $< -o - | \
	  $(BIN)/ibr-paste -s $(TEAPOT) -i - --name teapot -o - | \
	  $(BIN)/ibr-layer -s $(TEAPOT) -i - -o $@ delete 0

# Fig. 7.6a: the head cut (an ellipse in the main view; the second cut, --more, takes the
# back of the head, which the first cut uncovered).
$(OUT)/statue-headless.json: $(STATUE)
	$(BIN)/ibr-cut -s $(STATUE) --ellipse 318,68,27,29 -o - | \
	  $(BIN)/ibr-cut -s $(STATUE) -i - --ellipse 318,68,27,29 --more -o $@

# Fig. 7.6b: the statue without its ground; the teapot imported as the new head (placed as the
# teapot scene's view saw it), scaled about its centroid and moved onto the neck. Saved.
$(OUT)/statue-edited.json: $(OUT)/statue-headless.json $(OUT)/statue-mask.png $(OUT)/teapot-only.json
	$(BIN)/ibr-cut -s $(STATUE) -i $< --mask $(OUT)/statue-mask.png -o - | \
	  $(BIN)/ibr-paste -s $(STATUE) -i - --name statue -o - | \
	  $(BIN)/ibr-layer -s $(STATUE) -i - -o - delete 0 | \
	  $(BIN)/ibr-import -s $(STATUE) -i - --from $(TEAPOT) --from-state $(OUT)/teapot-only.json \
	    --name new-head -o - | \
	  $(BIN)/ibr-layer -s $(STATUE) -i - -o - scale 0.16 --about centroid | \
	  $(BIN)/ibr-layer -s $(STATUE) -i - -o - move --translate 0,-0.93,-1.2 | \
	  $(BIN)/ibr-layer -s $(STATUE) -i - -o $@ combine statue new-head

# Fig. 7.7: the edited statue imported into the office, placed on the desk by a transform
# (office world from statue world: a fifth of its size, standing on the desk top at y = 0.75),
# and a second display view orbited from the main one.
$(OUT)/office-statue.json: $(OFFICE) $(OUT)/statue-edited.json
	$(BIN)/ibr-import -s $(OFFICE) --from $(STATUE) --from-state $(OUT)/statue-edited.json \
	  --name statue --transform "0.22 0 0 -0.4  0 0.22 0 0.75  0 0 0.22 -1.78  0 0 0 1" -o - | \
	  $(BIN)/ibr-view -s $(OFFICE) -i - -o - add side --from main | \
	  $(BIN)/ibr-view -s $(OFFICE) -i - --view side -o $@ orbit 22,10

$(OUT)/statue-headless.png: $(OUT)/statue-headless.json
	$(BIN)/ibr-render -s $(STATUE) -i $< -o $@
$(OUT)/statue-edited.png: $(OUT)/statue-edited.json
	$(BIN)/ibr-render -s $(STATUE) -i $< -o $@
$(OUT)/office.png: $(OFFICE)
	$(BIN)/ibr-render -s $(OFFICE) -o $@
$(OUT)/office-statue.png: $(OUT)/office-statue.json
	$(BIN)/ibr-render -s $(OFFICE) -i $< -o $@
$(OUT)/office-statue-side.png: $(OUT)/office-statue.json
	$(BIN)/ibr-render -s $(OFFICE) -i $< --view side -o $@

$(OUT)/office-state.txt: $(OUT)/office-statue.json
	$(BIN)/ibr-info -s $(OFFICE) -i $< > $@
	tail -n +5 $@

clean:
	rm -rf $(OUT)

.PHONY: all clean
