# placeholder: datasets
