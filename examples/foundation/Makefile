# Foundation example: one analytic scene (ground plane, wall, two spheres; closed-form
# depth) written in the three input formats ibr-scene converts, each converted to a
# manifest, checked, described, and shown as a contact sheet.
#   make BIN=<folder of ibr tools> TESTBIN=<folder of make-analytic-scene> OUT=<output folder>
BIN ?= ../../build/tools
TESTBIN ?= ../../build/tests
OUT ?= out
N ?= 4
SIZE ?= 320 240

all: $(OUT)/native.txt $(OUT)/transforms.txt $(OUT)/colmap.txt $(OUT)/list.txt $(OUT)/sheet.png

$(OUT)/src/%/.done:
	$(TESTBIN)/make-analytic-scene $* $(OUT)/src/$* $(N) $(SIZE)
	touch $@

$(OUT)/transforms.json: $(OUT)/src/transforms/.done
	$(BIN)/ibr-scene --from-transforms $(OUT)/src/transforms/transforms.json -o $@

$(OUT)/colmap.json: $(OUT)/src/colmap/.done
	$(BIN)/ibr-scene --from-colmap $(OUT)/src/colmap/sparse --depth-dir $(OUT)/src/colmap/depth -o $@

$(OUT)/list.json: $(OUT)/src/list/.done
	$(BIN)/ibr-scene --from-list $(OUT)/src/list/list.txt -o $@

# --check loads every image and depth map; ibr-info describes the cameras.
define describe
	$(BIN)/ibr-scene --check $(1) > $@.tmp
	$(BIN)/ibr-info -s $(1) >> $@.tmp
	mv $@.tmp $@
	cat $@
endef

# The native manifest (all four camera forms, both depth kinds) is used where it was written.
$(OUT)/native.txt: $(OUT)/src/native/.done
	$(call describe,$(OUT)/src/native/scene.json)

$(OUT)/%.txt: $(OUT)/%.json
	$(call describe,$<)

$(OUT)/sheet.png: $(OUT)/transforms.json
	$(BIN)/ibr-info -s $< --sheet $@ --thumb 160 > /dev/null

clean:
	rm -rf $(OUT)

.PHONY: all clean
