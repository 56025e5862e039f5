% Sites and travel: how long a move lasts, from the sites of its two ends (R11).
% A place in no site is a site of its own. A move within a site lasts
% move_ticks; between two sites, what `travel` gives for the pair, else the
% kind duration `travel`, else move_ticks. moves.lp times each move with these.
%
% Reads:
%   in_site(P,S), travel(S1,S2,D), kind_duration(travel,D), move_ticks(M), place_of(J,P),
%   init_at(A,P)
% Defines:
%   site_of(P,S)       place P is in site S
%   gap(S1,S2,D)       a move from site S1 to site S2 (a pair given in travel) lasts D ticks
%   travel_ticks(D)    a move between two sites given no travel of their own lasts D ticks
%   varied             some move may last other than move_ticks (else every move lasts it)
%   shortest_move(D)   no move lasts less than D ticks (for the bounds)

% Define
place(P) :- place_of(_,P).
place(P) :- init_at(_,P).
site_of(P,S) :- in_site(P,S).
site_of(P,P) :- place(P), not in_site(P,_).

gap(S1,S2,D) :- travel(S1,S2,D).
gap(S2,S1,D) :- travel(S1,S2,D).
travel_ticks(D) :- kind_duration(travel,D).
travel_ticks(M) :- move_ticks(M), not kind_duration(travel,_).

varied :- gap(_,_,D), move_ticks(M), D != M.
varied :- travel_ticks(D), move_ticks(M), D != M.
shortest_move(D) :- D = #min{ M : move_ticks(M) ; T : travel_ticks(T) ; G : gap(_,_,G) }.
