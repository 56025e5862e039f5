% Spares held down: a spare's unstow needs every unit that holds it down, and
% every unit that comes before one, out of the way, as access.lp does for the
% acts at a unit's place (R14). Those units are in the dismantle set of every
% goal whose replacement they hold, and go back after the unstow unless they
% stay off. They guard the unstow only, not the spare's later puts.
%
% Reads:
%   holds_down(Y,X), replacement(G,X), before(Z,Y), seq(X,N,L,C), off(Y,S), on(Y,S),
%   init_status(Y,S)
% Defines:
%   restrains(Y,X)     while Y is attached, spare X cannot be unstowed
%   needed(G,U)        (also) U holds down goal G's replacement, or comes before one that does
%   prec(S1,S2)        (also) the restraints come off before the unstow and go back after it

% Define
restrains(Y,X) :- holds_down(Y,X).
restrains(Z,X) :- holds_down(Y,X), before(Z,Y).
needed(G,U) :- replacement(G,X), restrains(U,X).

unstow_of(X,act(X,N)) :- seq(X,N,_,unstow), restrains(_,X).
prec(S0,S) :- unstow_of(X,S), restrains(Y,X), off(Y,S0).
prec(S,S1) :- unstow_of(X,S), restrains(Y,X), on(Y,S1).

% Test
% a restraint that stays attached keeps its spare in place
:- unstow_of(X,_), restrains(Y,X), init_status(Y,attached), not off(Y,_).
