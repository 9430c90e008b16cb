# placeholder: tracker
