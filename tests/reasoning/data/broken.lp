x :- .
this is not asp
