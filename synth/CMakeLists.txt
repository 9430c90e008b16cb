# placeholder: synth
