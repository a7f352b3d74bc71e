# The thesis' painting and re-lighting figures on ibr-synth scenes: paint the teapot's spout red
# (Fig. 6.3) and see it from another view; add a specular highlight (Fig. 6.5a); remove light
# on the other side (Fig. 3.7c); import the teapot onto the dining table and darken a shadow
# under it (Fig. 7.5). Paint and light are per-reference-pixel colors in the state.
#   make BIN=<folder of ibr tools> OUT=<output folder>
BIN ?= ../../build/tools
OUT ?= out
TEAPOT = $(OUT)/teapot/scene.json
DINING = $(OUT)/dining/scene.json

all: $(OUT)/painted.png $(OUT)/painted-side.png $(OUT)/highlight.png $(OUT)/darkened.png \
     $(OUT)/table.png $(OUT)/table-shadow.png $(OUT)/table-state.txt

$(TEAPOT):
	$(BIN)/ibr-synth teapot -o $(OUT)/teapot --views 3 -q
$(DINING):
	$(BIN)/ibr-synth dining -o $(OUT)/dining --views 3 -q

# Ground-truth masks of the main view (the first reference camera, exported as a camera file
# by one rule of its own: with make -j, two rules writing it would race).
$(OUT)/teapot-main.json: $(TEAPOT)
	$(BIN)/ibr-view -s $(TEAPOT) -o $@ export
$(OUT)/spout-mask.png: $(OUT)/teapot-main.json
	$(BIN)/ibr-synth teapot --render $< --without ground,wall,body,lid,handle -o $@
$(OUT)/teapot-mask.png: $(OUT)/teapot-main.json
	$(BIN)/ibr-synth teapot --render $< --without ground,wall -o $@

# Fig. 6.3: the spout painted red in the main view, and a second display view to see it from.
$(OUT)/painted.json: $(OUT)/spout-mask.png
	$(BIN)/ibr-paint -s $(TEAPOT) --stencil $< --color "#c81010" -o - | \
	  $(BIN)/ibr-view -s $(TEAPOT) -i - -o - add side --from main | \
	  $(BIN)/ibr-view -s $(TEAPOT) -i - --view side -o $@ orbit 35,10

# Fig. 6.5a: white light, a high specular exponent, d = the normal at the upper right of the
# body, painted over the body.
$(OUT)/highlight.json: $(OUT)/painted.json
	$(BIN)/ibr-relight -s $(TEAPOT) -i $< --add --light-color "#ffffff" --brightness 0.9 \
	  --specular 40 --direction-from 370,215 --ellipse 300,270,125,95 -o $@

# Fig. 3.7c: light removed on the other side (a black light: diffuse, scaled by the color).
$(OUT)/darkened.json: $(OUT)/highlight.json
	$(BIN)/ibr-relight -s $(TEAPOT) -i $< --subtract --light-color "#000000" --brightness 0.6 \
	  --specular 2 --direction-from 205,270 --stroke "190,220;200,290;240,340" --brush 70 -o $@

# Fig. 7.5: the lit teapot alone (cut with its mask, pasted, the rest deleted) imported onto the
# dining table (0.15 of its size, standing on the table top at y = 0.75); then the table
# layer made active and a shadow darkened on it, under the teapot.
$(OUT)/teapot-only.json: $(OUT)/darkened.json $(OUT)/teapot-mask.png
	$(BIN)/ibr-cut -s $(TEAPOT) -i $< --mask $(OUT)/teapot-mask.png -o - | \
	  $(BIN)/ibr-paste -s $(TEAPOT) -i - --name teapot -o - | \
	  $(BIN)/ibr-layer -s $(TEAPOT) -i - -o $@ delete 0
$(OUT)/table.json: $(DINING) $(OUT)/teapot-only.json
	$(BIN)/ibr-import -s $(DINING) --from $(TEAPOT) --from-state $(OUT)/teapot-only.json \
	  --name teapot --transform "0.15 0 0 -0.15  0 0.15 0 0.751  0 0 0.15 -0.1  0 0 0 1" -o $@
$(OUT)/table-shadow.json: $(OUT)/table.json
	$(BIN)/ibr-layer -s $(DINING) -i $< -o - activate 0 | \
	  $(BIN)/ibr-relight -s $(DINING) -i - --subtract --light-color "#000000" --brightness 0.6 \
	    --specular 0 --direction 0,1,0 --ellipse 292,331,80,13 -o $@

$(OUT)/painted.png: $(OUT)/painted.json
	$(BIN)/ibr-render -s $(TEAPOT) -i $< -o $@
$(OUT)/painted-side.png: $(OUT)/painted.json
	$(BIN)/ibr-render -s $(TEAPOT) -i $< --view side -o $@
$(OUT)/highlight.png: $(OUT)/highlight.json
	$(BIN)/ibr-render -s $(TEAPOT) -i $< -o $@
$(OUT)/darkened.png: $(OUT)/darkened.json
	$(BIN)/ibr-render -s $(TEAPOT) -i $< -o $@
$(OUT)/table.png: $(OUT)/table.json
	$(BIN)/ibr-render -s $(DINING) -i $< -o $@
$(OUT)/table-shadow.png: $(OUT)/table-shadow.json
	$(BIN)/ibr-render -s $(DINING) -i $< -o $@

$(OUT)/table-state.txt: $(OUT)/table-shadow.json
	$(BIN)/ibr-info -s $(DINING) -i $< > $@
	tail -n +5 $@

clean:
	rm -rf $(OUT)

.PHONY: all clean
