# Units by CGS dimensions (JS_DIM_CGS), internal values of every dimension.
js_unit_test(test_units)
