% The paper's default with a weak exception (section 3.1): "normally robots cannot climb
% stairs", humanoids being abnormal with respect to that default. The answer set holds
% -clmbstair(peoplebot) and says nothing about nao.

% Default rule.
-clmbstair(X) :- robot(X), not ab(d_clmbstair(X)).

robot(X) :- wheeled(X).
robot(X) :- humanoid(X).
ab(d_clmbstair(X)) :- humanoid(X).

% Specific data.
wheeled(peoplebot).
humanoid(nao).
